/* SPDX-License-Identifier: BSD-2-Clause */
/* test_sim.c -- forward dynamics on ODE (lib/sim.c) against closed forms:
 * pendulum periods (small angle and the exact elliptic-integral period),
 * energy of a passive 3-D chain, a free rigid body's energy and angular
 * momentum, exact coupled-knee kinematics, a muscle at
 * locked posture reaching its isometric force, and step convergence of the
 * full default model; the fast mode: its fit (lib/surrogate.c) against the
 * exact paths, its step convergence and its distance to the default mode. */
#include "msk.h"
#include "msk_sim.h"
#include "msk_surrogate.h"
#include "tap.h"

#include <stdlib.h>

#define PI 3.14159265358979323846
#define DEG (PI / 180)
#define G 9.80665
/* peak hip flexion of the Fig. 15 run (hip-flexion_r at full excitation, 1 s,
 * pelvis fixed), deg, sampled every step: earlier verified output */
#define GOLD_PEAK 85.4245474344
#define GOLD_PEAK_FAST 85.5116739662

static void taxis(msk_taxis *a, double x, double y, double z, int coord, int identity)
{
	a->axis[0] = x; a->axis[1] = y; a->axis[2] = z;
	a->coord = coord;
	if (identity) msk_fn_set(&a->fn, MSK_FN_LINEAR, 2, NULL, (double[]){ 1, 0 });
	else msk_fn_set(&a->fn, MSK_FN_CONST, 1, NULL, (double[]){ 0 });
}

static void clear_joint(msk_joint *j)
{
	int k;
	for (k = 0; k < 6; k++) msk_fn_clear(&j->ax[k].fn);
}

static int add_body(msk_model *m, const char *name, double mass, double cy, double Ixx, double Iyy, double Izz)
{
	msk_body b;
	memset(&b, 0, sizeof b);
	snprintf(b.name, sizeof b.name, "%s", name);
	b.mass = mass;
	b.com[1] = cy;
	b.inertia[0] = Ixx; b.inertia[1] = Iyy; b.inertia[2] = Izz;
	b.joint = -1;
	return msk_model_add_body(m, &b);
}

static int add_coord(msk_model *m, const char *name, int joint, double lo, double hi, int clamped)
{
	msk_coord c;
	memset(&c, 0, sizeof c);
	snprintf(c.name, sizeof c.name, "%s", name);
	c.type = MSK_COORD_ROT;
	c.joint = joint;
	c.lo = lo; c.hi = hi; c.clamped = clamped;
	c.indep = -1;
	msk_fn_set(&c.couple, MSK_FN_CONST, 1, NULL, (double[]){ 0 });
	{
		int r = msk_model_add_coord(m, &c);
		msk_fn_clear(&c.couple);
		return r;
	}
}

/* ground -> pin about z -> bob (mass M, centre L below the pin) */
static msk_model *pendulum(double M, double L, double Ic)
{
	msk_model *m = msk_model_new();
	msk_joint j;
	int b = add_body(m, "bob", M, -L, Ic, Ic, Ic);
	memset(&j, 0, sizeof j);
	snprintf(j.name, sizeof j.name, "pin");
	snprintf(j.kind, sizeof j.kind, "custom");
	j.parent = 0; j.child = b;
	j.p_loc[1] = 1.0;
	taxis(&j.ax[0], 0, 0, 1, 0, 1);
	taxis(&j.ax[1], 1, 0, 0, -1, 0);
	taxis(&j.ax[2], 0, 1, 0, -1, 0);
	taxis(&j.ax[3], 1, 0, 0, -1, 0);
	taxis(&j.ax[4], 0, 1, 0, -1, 0);
	taxis(&j.ax[5], 0, 0, 1, -1, 0);
	msk_model_add_joint(m, &j);
	clear_joint(&j);
	add_coord(m, "theta", 0, -PI, PI, 0);
	return m;
}

/* complete elliptic integral of the first kind by the AGM */
static double ellK(double k)
{
	double a = 1, b = sqrt(1 - k * k);
	int i;
	for (i = 0; i < 30; i++) { double t = 0.5 * (a + b); b = sqrt(a * b); a = t; }
	return PI / (2 * a);
}

/* period of the pendulum started at rest at th0, from the downward zero
 * crossings of theta (linear interpolation) */
static double period(double th0, double h)
{
	msk_model *m = pendulum(2.0, 0.5, 0.01);
	msk_sim_opts o;
	msk_sim *s = NULL;
	msk_err err;
	double q0 = th0, prev, tc[3], T = NAN;
	int n = 0, i;
	msk_sim_opts_default(&o);
	o.step = h;
	o.q0 = &q0;
	if (msk_sim_new(m, &o, &s, &err)) { printf("# %s\n", err.msg); msk_model_free(m); return NAN; }
	prev = msk_sim_q(s)[0];
	for (i = 0; i < 200000 && n < 3; i++) {
		double t0 = msk_sim_time(s), x;
		if (msk_sim_step(s, &err)) break;
		x = msk_sim_q(s)[0];
		if (prev > 0 && x <= 0) tc[n++] = t0 + h * prev / (prev - x);
		prev = x;
	}
	if (n == 3) T = tc[2] - tc[1];
	msk_sim_free(s);
	msk_model_free(m);
	return T;
}

static void test_pendulum(void)
{
	double M = 2.0, L = 0.5, Ic = 0.01, IO = Ic + M * L * L;
	double T0 = 2 * PI * sqrt(IO / (M * G * L)), T, th;
	T = period(0.5 * DEG, 1e-3);
	near(T / T0, 1, 1e-4, "small-angle pendulum period (0.5 deg, h = 1 ms) vs 2 pi sqrt(I/(m g l)) = %.6f s", T0);
	th = 90 * DEG;
	T = period(th, 1e-3);
	near(T / (4 * sqrt(IO / (M * G * L)) * ellK(sin(th / 2))), 1, 1e-4,
	     "large-angle pendulum period (90 deg) vs 4 sqrt(I/(m g l)) K(sin 45 deg) = %.6f s",
	     4 * sqrt(IO / (M * G * L)) * ellK(sin(th / 2)));
	th = 150 * DEG;
	T = period(th, 1e-3);
	near(T / (4 * sqrt(IO / (M * G * L)) * ellK(sin(th / 2))), 1, 1e-4,
	     "large-angle pendulum period (150 deg) vs the elliptic integral (%.6f s)",
	     4 * sqrt(IO / (M * G * L)) * ellK(sin(th / 2)));
}

/* initial speeds through msk_sim_opts.qd0: the pendulum (no passive table
 * entry, no damping) released at th0 with speed w; the first step is the
 * leapfrog start (lib/sim.c): the speed it reports is the half-step one,
 * qd = w - (h / 2) (M g L / I) sin th0, and q1 = th0 + h qd (the Taylor
 * expansion of the exact motion to second order) */
static void test_initial_speed(void)
{
	msk_model *m = pendulum(2.0, 0.5, 0.01);
	msk_sim_opts o;
	msk_sim *s = NULL;
	msk_err err;
	double th0 = 0.3, w = -1.7, h = 1e-3, I = 0.01 + 2.0 * 0.25, qd1 = w - 0.5 * h * 2.0 * G * 0.5 / I * sin(th0);
	msk_sim_opts_default(&o);
	o.step = h;
	o.q0 = &th0; o.qd0 = &w;
	if (msk_sim_new(m, &o, &s, &err)) { ok(0, "%s", err.msg); msk_model_free(m); return; }
	near(msk_sim_qd(s)[0], w, 0, "qd0: initial speed %.2f rad/s before the first step", w);
	ok(msk_sim_step(s, &err) == 0, "first step");
	near(msk_sim_qd(s)[0], qd1, 1e-9, "qd0: speed after one step w - (h / 2) (M g L / I) sin th0 = %.9f rad/s", qd1);
	near(msk_sim_q(s)[0], th0 + h * qd1, 1e-9, "qd0: angle after one step th0 + h qd1 = %.9f rad", th0 + h * qd1);
	msk_sim_free(s);
	msk_model_free(m);
}

/* ground -> ball (z-x-y, like the hip) -> thigh -> knee-like joint -> shank.
 * coupled: the knee also rotates about y by 0.15 theta and slides along y/z
 * (a walker-knee-like coupled joint); otherwise a plain hinge about x. */
static msk_model *chain(int coupled)
{
	msk_model *m = msk_model_new();
	msk_joint j;
	int b1 = add_body(m, "thigh", 9.3, -0.17, 0.1339, 0.0351, 0.1412);
	int b2 = add_body(m, "shank", 3.7, -0.1867, 0.0504, 0.0051, 0.0511);
	memset(&j, 0, sizeof j);
	snprintf(j.name, sizeof j.name, "hip");
	j.parent = 0; j.child = b1;
	j.p_loc[1] = 1.0;
	taxis(&j.ax[0], 0, 0, 1, 0, 1);
	taxis(&j.ax[1], 1, 0, 0, 1, 1);
	taxis(&j.ax[2], 0, 1, 0, 2, 1);
	taxis(&j.ax[3], 1, 0, 0, -1, 0);
	taxis(&j.ax[4], 0, 1, 0, -1, 0);
	taxis(&j.ax[5], 0, 0, 1, -1, 0);
	msk_model_add_joint(m, &j);
	clear_joint(&j);
	memset(&j, 0, sizeof j);
	snprintf(j.name, sizeof j.name, "knee");
	j.parent = b1; j.child = b2;
	j.p_loc[1] = -0.4;
	taxis(&j.ax[0], 1, 0, 0, 3, 1);
	taxis(&j.ax[1], 0, 0, 1, -1, 0);
	taxis(&j.ax[2], 0, 1, 0, -1, 0);
	taxis(&j.ax[3], 0, 1, 0, -1, 0);
	taxis(&j.ax[4], 0, 0, 1, -1, 0);
	taxis(&j.ax[5], 1, 0, 0, -1, 0);
	if (coupled) {
		j.ax[2].coord = 3;
		msk_fn_set(&j.ax[2].fn, MSK_FN_LINEAR, 2, NULL, (double[]){ 0.15, 0 });
		j.ax[3].coord = 3;
		msk_fn_set(&j.ax[3].fn, MSK_FN_POLY, 3, NULL, (double[]){ 0, 0.002, 0.001 });
		j.ax[4].coord = 3;
		msk_fn_set(&j.ax[4].fn, MSK_FN_POLY, 3, NULL, (double[]){ 0, 0.004, -0.0015 });
	}
	msk_model_add_joint(m, &j);
	clear_joint(&j);
	add_coord(m, "hip_flexion", 0, -PI, PI, 0);
	add_coord(m, "hip_adduction", 0, -PI, PI, 0);
	add_coord(m, "hip_rotation", 0, -PI, PI, 0);
	add_coord(m, "knee", 1, -PI, PI, 0);
	return m;
}

static void test_energy(void)
{
	msk_model *m = chain(0), *mc = chain(1);
	msk_sim_opts o;
	msk_sim *s = NULL;
	msk_err err;
	double q0[4] = { 60 * DEG, 20 * DEG, 10 * DEG, 30 * DEG }, qd0[4] = { 0, 1.0, 2.0, -1.0 };
	double E0, Emin, dEmax = 0, K, U, ref, Umin;
	int i, rc = 0;
	msk_pose P[3];
	msk_sim_opts_default(&o);
	o.q0 = q0; o.qd0 = qd0;
	o.no_passive = 1;      /* the chain's coordinate names are in the passive table */
	/* ODE's stepper is first order: the energy error is 0.22 %% at 1 ms,
	 * 0.11 %% at 0.5 ms, 0.06 %% at 0.25 ms (measured) */
	o.step = 0.25e-3;
	ok(msk_sim_new(m, &o, &s, &err) == 0, "3-D chain (ball + hinge) built");
	/* lowest potential: hanging straight down */
	Umin = 9.3 * G * (1.0 - 0.17) + 3.7 * G * (1.0 - 0.4 - 0.1867);
	E0 = msk_sim_energy(s, &K, &U);
	ref = E0 - Umin;
	Emin = E0;
	for (i = 0; i < (int)(10 / o.step + 0.5) && !rc; i++) {
		double E;
		rc = msk_sim_step(s, &err);
		E = msk_sim_energy(s, NULL, NULL);
		if (fabs(E - E0) > dEmax) dEmax = fabs(E - E0);
		if (E < Emin) Emin = E;
	}
	ok(rc == 0, "10 s passive run without divergence (%s)", rc ? err.msg : "");
	ok(dEmax / ref <= 1e-3, "passive frictionless 3-D chain: energy within 0.1 %% over 10 s at h = %g ms "
	   "(max |E - E0| = %.3g J of %.4g J above the rest energy: %.4f %%)", o.step * 1e3, dEmax, ref, 100 * dEmax / ref);
	/* poses of the ODE bodies = kinematics of the coordinates */
	{
		double qq[4];
		memcpy(qq, msk_sim_q(s), sizeof qq);
		msk_kin_poses(m, qq, P);
		msk_pose X;
		msk_sim_body_pose(s, 2, &X);
		near(X.p[0] - P[2].p[0] + X.p[1] - P[2].p[1] + X.p[2] - P[2].p[2], 0, 1e-12, "shank pose = kinematics of q");
	}
	msk_sim_free(s);
	/* the coupled knee: pose always on the coupled kinematics; energy drift
	 * from the re-aimed hinge is first order in h */
	{
		double dE[2];
		int r;
		for (r = 0; r < 2; r++) {
			double hh = r ? 0.25e-3 : 1e-3, maxp = 0;
			int n = (int)(2.0 / hh + 0.5);
			o.step = hh;
			s = NULL;
			if (msk_sim_new(mc, &o, &s, &err)) { ok(0, "coupled chain: %s", err.msg); return; }
			E0 = msk_sim_energy(s, NULL, NULL);
			dE[r] = 0;
			for (i = 0; i < n; i++) {
				double E, qq[4];
				const double *c;
				msk_pose X, Pk[3];
				if (msk_sim_step(s, &err)) break;
				E = msk_sim_energy(s, NULL, NULL);
				if (fabs(E - E0) > dE[r]) dE[r] = fabs(E - E0);
				/* the ODE shank body vs the exact coupled kinematics */
				memcpy(qq, msk_sim_q(s), sizeof qq);
				msk_kin_poses(mc, qq, Pk);
				msk_sim_body_pose(s, 2, &X);
				c = X.p;
				{
					double e = fabs(c[0] - Pk[2].p[0]) + fabs(c[1] - Pk[2].p[1]) + fabs(c[2] - Pk[2].p[2]);
					if (e > maxp) maxp = e;
				}
			}
			ok(i == n, "coupled chain: 2 s at h = %g ms", hh * 1e3);
			near(maxp, 0, 1e-12, "coupled knee: shank on the exact coupled pose at every step (h = %g ms)", hh * 1e3);
			msk_sim_free(s);
		}
		/* the re-aimed hinge is first order: a quarter of the step, about a
		 * quarter of the error (0.25 expected, up to 0.35 accepted) */
		ok(dE[1] < 0.35 * dE[0], "coupled knee: energy error first order in the step (%.3g J at 1 ms, %.3g J at 0.25 ms: %.3f %% of %.4g J)",
		   dE[0], dE[1], 100 * dE[1] / ref, ref);
	}
	msk_model_free(m);
	msk_model_free(mc);
}

/* A free rigid body: a ball joint at its centre of mass, no gravity, the
 * body spinning mostly about its largest principal axis with a wobble, so
 * w is not along a principal axis and Euler's gyroscopic torque
 * -w x (I w) turns it (lib/sim.c, sim_gyro).  Closed form: the kinetic
 * energy and the angular momentum in the world frame stay constant.  The
 * momentum is read from the poses: w_{n-1/2} from R_n R_{n-1}^T, the
 * inertia at the mid-step rotation.  The errors over 2 s at h and h/2 show
 * the order: measured at 1 ms 5.6e-7 (K) and 1.6e-5 (L), at 0.5 ms
 * 1.4e-7 and 3.9e-6: ratios 3.9 and 4.0, second order (w_n from the last
 * step's change, sim_gyro).  Without the term (ODE's gyroscopic mode off,
 * as before) K stays to 1e-15 but L turns by 30 % of itself in 2 s, at
 * any step.  Bounds: both errors at 1 ms below 1e-4, and the 1 ms / 0.5 ms
 * ratios > 3 (second order gives 4, first order 2). */
static void test_free_body(void)
{
	double I[3] = { 0.05, 0.08, 0.12 }, err_k[2], err_l[2];
	int r;
	for (r = 0; r < 2; r++) {
		msk_model *m = msk_model_new();
		msk_joint j;
		msk_sim_opts o;
		msk_sim *s = NULL;
		msk_err err;
		msk_pose X;
		double q0[3] = { 0, 0, 0 }, qd0[3] = { 6.0, 1.5, -1.0 }, h = r ? 0.5e-3 : 1e-3;
		double Rp[9], K0 = 0, L0[3] = { 0, 0, 0 }, dK = 0, dL = 0, nL = 0;
		int i, k, b = add_body(m, "top", 2.0, 0, I[0], I[1], I[2]), n = (int)(2.0 / h + 0.5), rc = 0;
		memset(&j, 0, sizeof j);
		snprintf(j.name, sizeof j.name, "ball");
		j.parent = 0; j.child = b;
		j.p_loc[1] = 1.0;
		taxis(&j.ax[0], 0, 0, 1, 0, 1);
		taxis(&j.ax[1], 1, 0, 0, 1, 1);
		taxis(&j.ax[2], 0, 1, 0, 2, 1);
		taxis(&j.ax[3], 1, 0, 0, -1, 0);
		taxis(&j.ax[4], 0, 1, 0, -1, 0);
		taxis(&j.ax[5], 0, 0, 1, -1, 0);
		msk_model_add_joint(m, &j);
		clear_joint(&j);
		add_coord(m, "r1", 0, -4 * PI, 4 * PI, 0);
		add_coord(m, "r2", 0, -4 * PI, 4 * PI, 0);
		add_coord(m, "r3", 0, -4 * PI, 4 * PI, 0);
		m->gravity[0] = m->gravity[1] = m->gravity[2] = 0;
		msk_sim_opts_default(&o);
		o.q0 = q0; o.qd0 = qd0; o.step = h;
		o.no_passive = 1;
		o.damping = 0;
		if ((rc = msk_sim_new(m, &o, &s, &err))) { ok(0, "free body: %s", err.msg); msk_model_free(m); return; }
		msk_sim_body_pose(s, b, &X);
		memcpy(Rp, X.R, sizeof Rp);
		for (i = 0; i < n && !rc; i++) {
			double dR[9], w[3], th, Rh[9], Rm[9], wb[3], L[3], K;
			if ((rc = msk_sim_step(s, &err))) break;
			msk_sim_body_pose(s, b, &X);
			/* dR = R_n R_{n-1}^T = rotation by h w_{n-1/2} */
			for (k = 0; k < 9; k++) dR[k] = 0;
			for (k = 0; k < 3; k++) { int a, c; for (a = 0; a < 3; a++) for (c = 0; c < 3; c++) dR[3 * a + c] += X.R[3 * a + k] * Rp[3 * c + k]; }
			w[0] = 0.5 * (dR[7] - dR[5]); w[1] = 0.5 * (dR[2] - dR[6]); w[2] = 0.5 * (dR[3] - dR[1]);
			th = msk_v3_norm(w);
			if (th > 0) { double f = asin(fmin(1, th)) / th / h; for (k = 0; k < 3; k++) w[k] *= f; }
			msk_rot_axis(w, 0.5 * h * msk_v3_norm(w), Rh);
			msk_m3_mul(Rh, Rp, Rm);
			msk_m3_tvec(Rm, w, wb);
			for (k = 0; k < 3; k++) wb[k] *= I[k];
			msk_m3_vec(Rm, wb, L);
			msk_sim_energy(s, &K, NULL);
			memcpy(Rp, X.R, sizeof Rp);
			if (i == 0) { K0 = K; memcpy(L0, L, sizeof L0); nL = msk_v3_norm(L); continue; }
			if (fabs(K - K0) / K0 > dK) dK = fabs(K - K0) / K0;
			for (k = 0; k < 3; k++) L[k] -= L0[k];
			if (msk_v3_norm(L) / nL > dL) dL = msk_v3_norm(L) / nL;
		}
		ok(rc == 0, "free body: 2 s at h = %g ms (%s)", h * 1e3, rc ? err.msg : "ok");
		err_k[r] = dK; err_l[r] = dL;
		printf("# free body, h = %g ms: kinetic energy within %.3g, world angular momentum within %.3g (relative, over 2 s)\n", h * 1e3, dK, dL);
		msk_sim_free(s);
		msk_model_free(m);
	}
	ok(err_k[0] < 1e-4 && err_l[0] < 1e-4, "free rigid body, h = 1 ms: kinetic energy (%.3g) and world angular momentum (%.3g) constant within 1e-4 over 2 s", err_k[0], err_l[0]);
	ok(err_k[1] * 3 < err_k[0] && err_l[1] * 3 < err_l[0], "free rigid body: second order in h: errors at 1 ms / 0.5 ms = %.2f (energy), %.2f (momentum) > 3",
	   err_k[0] / err_k[1], err_l[0] / err_l[1]);
}

/* The chain of test_energy hanging from a free root with six coordinates of
 * its own, as OpenSim's ground_pelvis CustomJoint writes it (rotations
 * tilt z, list x, rotation y; translations x, y, z; identity functions):
 * the simulation maps it to an ODE free body and reads the coordinates
 * back from the body's pose (lib/sim_kin.c, sim_root_coords). */
static msk_model *floating_chain(void)
{
	msk_model *m = msk_model_new();
	msk_joint j;
	int k, pel = add_body(m, "pelvis", 11.0, 0.02, 0.10, 0.09, 0.05);
	int b1 = add_body(m, "thigh", 9.3, -0.17, 0.1339, 0.0351, 0.1412);
	int b2 = add_body(m, "shank", 3.7, -0.1867, 0.0504, 0.0051, 0.0511);
	static const char *rn[6] = { "pelvis_tilt", "pelvis_list", "pelvis_rotation", "pelvis_tx", "pelvis_ty", "pelvis_tz" };
	memset(&j, 0, sizeof j);
	snprintf(j.name, sizeof j.name, "ground_pelvis");
	j.parent = 0; j.child = pel;
	taxis(&j.ax[0], 0, 0, 1, 0, 1);
	taxis(&j.ax[1], 1, 0, 0, 1, 1);
	taxis(&j.ax[2], 0, 1, 0, 2, 1);
	taxis(&j.ax[3], 1, 0, 0, 3, 1);
	taxis(&j.ax[4], 0, 1, 0, 4, 1);
	taxis(&j.ax[5], 0, 0, 1, 5, 1);
	msk_model_add_joint(m, &j);
	clear_joint(&j);
	memset(&j, 0, sizeof j);
	snprintf(j.name, sizeof j.name, "hip");
	j.parent = pel; j.child = b1;
	j.p_loc[1] = -0.08; j.p_loc[2] = 0.08;
	taxis(&j.ax[0], 0, 0, 1, 6, 1);
	taxis(&j.ax[1], 1, 0, 0, 7, 1);
	taxis(&j.ax[2], 0, 1, 0, 8, 1);
	taxis(&j.ax[3], 1, 0, 0, -1, 0);
	taxis(&j.ax[4], 0, 1, 0, -1, 0);
	taxis(&j.ax[5], 0, 0, 1, -1, 0);
	msk_model_add_joint(m, &j);
	clear_joint(&j);
	memset(&j, 0, sizeof j);
	snprintf(j.name, sizeof j.name, "knee");
	j.parent = b1; j.child = b2;
	j.p_loc[1] = -0.4;
	taxis(&j.ax[0], 0, 0, 1, 9, 1);
	taxis(&j.ax[1], 1, 0, 0, -1, 0);
	taxis(&j.ax[2], 0, 1, 0, -1, 0);
	taxis(&j.ax[3], 1, 0, 0, -1, 0);
	taxis(&j.ax[4], 0, 1, 0, -1, 0);
	taxis(&j.ax[5], 0, 0, 1, -1, 0);
	msk_model_add_joint(m, &j);
	clear_joint(&j);
	for (k = 0; k < 6; k++) {
		add_coord(m, rn[k], 0, -4 * PI, 4 * PI, 0);
		if (k >= 3) m->coord[k].type = MSK_COORD_TRANS;
	}
	add_coord(m, "hip_flexion", 1, -PI, PI, 0);
	add_coord(m, "hip_adduction", 1, -PI, PI, 0);
	add_coord(m, "hip_rotation", 1, -PI, PI, 0);
	add_coord(m, "knee", 2, -PI, PI, 0);
	return m;
}

/* the system's centre of mass, linear momentum, angular momentum about
 * the ground origin (ODE's half-step velocities), from the bodies */
static void system_momenta(const msk_model *m, const msk_sim *s, double c[3], double p[3], double L[3])
{
	double M = 0;
	int b, k;
	for (k = 0; k < 3; k++) c[k] = p[k] = L[k] = 0;
	for (b = 1; b < m->nbody; b++) {
		msk_pose X;
		double x[3], v[3], w[3], Iw[3], wb[3], r[3];
		const double *I = m->body[b].inertia;
		msk_sim_body_pose(s, b, &X);
		msk_pose_apply(&X, m->body[b].com, x);
		msk_sim_body_vel(s, b, x, v, w);
		msk_m3_tvec(X.R, w, wb);
		Iw[0] = I[0] * wb[0] + I[3] * wb[1] + I[4] * wb[2];
		Iw[1] = I[3] * wb[0] + I[1] * wb[1] + I[5] * wb[2];
		Iw[2] = I[4] * wb[0] + I[5] * wb[1] + I[2] * wb[2];
		msk_m3_vec(X.R, Iw, w);
		msk_v3_cross(x, v, r);
		for (k = 0; k < 3; k++) {
			c[k] += m->body[b].mass * x[k];
			p[k] += m->body[b].mass * v[k];
			L[k] += m->body[b].mass * r[k] + w[k];
		}
		M += m->body[b].mass;
	}
	for (k = 0; k < 3; k++) c[k] /= M;
}

/* An imported-style free root (six coordinates of its own, simulate -F):
 *  - under gravity, no contact: the system's centre of mass falls at g
 *    while the joints swing: from the state after the first step (c1, and
 *    the momentum p1 of the half-step velocities), leapfrog's closed form
 *    c(tau) = c1 + tau (p1/M + g h/2) + g tau^2/2, exact for a constant
 *    force; the root's coordinates read back give its ODE pose;
 *  - no gravity: linear and angular momentum and energy constant while
 *    the hip and knee move (passive moments off, no damping).
 * The reference is the state after the first step: the leapfrog start
 * (lib/sim.c) averages the speeds in coordinates, which changes the
 * momentum of a floating system once by O(h) (6.8e-4 relative here at
 * 1 ms); from then on, measured: COM within 6.5e-7 m of the closed form,
 * linear momentum within 1.0e-6, angular within 6.5e-5, energy within
 * 4.8e-7 (relative; bounds 10x those, a lost root twist misses by m/s). */
static void test_free_root_coords(void)
{
	int r;
	for (r = 0; r < 2; r++) {
		msk_model *m = floating_chain();
		msk_sim_opts o;
		msk_sim *s = NULL;
		msk_err err;
		double q0[10] = { 10 * DEG, -5 * DEG, 20 * DEG, 0.1, 0.95, -0.05, 40 * DEG, 15 * DEG, -10 * DEG, -30 * DEG };
		double qd0[10] = { 0.5, -0.3, 0.2, 0.4, 1.0, -0.2, 2.0, -1.0, 1.5, -3.0 };
		double c0[3], p0[3], L0[3], c[3], p[3], L[3], M = 0, E0 = 0, dc = 0, dp = 0, dL = 0, dE = 0, dq = 0, t, t1 = 0, h;
		int i, k, b, rc = 0, n = 500;
		for (b = 1; b < m->nbody; b++) M += m->body[b].mass;
		if (r) m->gravity[0] = m->gravity[1] = m->gravity[2] = 0;
		msk_sim_opts_default(&o);
		o.q0 = q0; o.qd0 = qd0; o.free_pelvis = 1;
		o.no_passive = 1; o.damping = 0;
		h = o.step;
		if ((rc = msk_sim_new(m, &o, &s, &err))) { ok(0, "free root with coordinates: %s", err.msg); msk_model_free(m); return; }
		ok(msk_sim_body_free(s, 1) == 2 && msk_sim_coord_free(s, 0) && msk_sim_coord_free(s, 5), "ground_pelvis with six coordinates is the free root, its coordinates are the state");
		for (i = 1; i <= n && !rc; i++) {
			msk_pose X, Y;
			double mx = 0;
			if ((rc = msk_sim_step(s, &err))) break;
			t = msk_sim_time(s);
			system_momenta(m, s, c, p, L);
			if (i == 1) {
				memcpy(c0, c, sizeof c0); memcpy(p0, p, sizeof p0); memcpy(L0, L, sizeof L0);
				E0 = msk_sim_energy(s, NULL, NULL);
				t1 = t;
			} else if (!r) {
				double tau = t - t1;
				for (k = 0; k < 3; k++) {
					double ce = c0[k] + tau * (p0[k] / M + 0.5 * m->gravity[k] * h) + 0.5 * m->gravity[k] * tau * tau;
					if (fabs(c[k] - ce) > dc) dc = fabs(c[k] - ce);
				}
			} else {
				double E = msk_sim_energy(s, NULL, NULL);
				for (k = 0; k < 3; k++) {
					if (fabs(p[k] - p0[k]) > dp) dp = fabs(p[k] - p0[k]);
					if (fabs(L[k] - L0[k]) > dL) dL = fabs(L[k] - L0[k]);
				}
				if (fabs(E - E0) > dE) dE = fabs(E - E0);
			}
			/* the chart: msk_kin_joint at the read-back coordinates = the ODE pose */
			msk_kin_joint(m, 0, msk_sim_q(s), &X);
			msk_sim_body_pose(s, 1, &Y);
			for (k = 0; k < 9; k++) mx = fmax(mx, fabs(X.R[k] - Y.R[k]));
			for (k = 0; k < 3; k++) mx = fmax(mx, fabs(X.p[k] - Y.p[k]));
			if (mx > dq) dq = mx;
		}
		ok(rc == 0, "free root with coordinates, %s: 0.5 s (%s)", r ? "no gravity" : "gravity", rc ? err.msg : "ok");
		ok(dq < 1e-10, "free root: the coordinates read back give the body's pose within %.3g", dq);
		if (!r) {
			/* with the root's initial speeds ignored the COM would rise by
			 * 0 instead of v0y = 1.2 m/s: the check needs |v0y| > 0.1 */
			ok(dc < 1e-5 && fabs(p0[1] / M) > 0.1, "free root under gravity: the system's COM follows c1 + (v1 + g h/2) tau + g tau^2/2 within %.3g m over 0.5 s (v1y %.3f m/s), the joints swinging", dc, p0[1] / M);
		} else {
			double nL = msk_v3_norm(L0), np = msk_v3_norm(p0);
			ok(dp / np < 1e-5, "free root, no gravity: linear momentum constant within %.3g (relative)", dp / np);
			ok(dL / nL < 1e-3, "free root, no gravity: angular momentum constant within %.3g (relative) while hip and knee move", dL / nL);
			ok(dE / E0 < 1e-5, "free root, no gravity, passive off: energy constant within %.3g (relative, %.4g J)", dE / E0, E0);
		}
		msk_sim_free(s);
		msk_model_free(m);
	}
}

/* a joint stop holds: the pendulum released at 60 deg with stops at +-30 deg */
static void test_stops(void)
{
	msk_model *m = pendulum(2.0, 0.5, 0.01);
	msk_sim_opts o;
	msk_sim *s = NULL;
	msk_err err;
	double q0 = 25 * DEG, qd = 3.0, lo = 1e9, hi = -1e9;
	int i;
	m->coord[0].clamped = 1;
	m->coord[0].lo = -30 * DEG;
	m->coord[0].hi = 30 * DEG;
	msk_sim_opts_default(&o);
	o.stop_k = 0;          /* rigid stops */
	o.q0 = &q0; o.qd0 = &qd;
	if (msk_sim_new(m, &o, &s, &err)) { ok(0, "%s", err.msg); return; }
	for (i = 0; i < 3000; i++) {
		double x;
		if (msk_sim_step(s, &err)) break;
		x = msk_sim_q(s)[0];
		if (x < lo) lo = x;
		if (x > hi) hi = x;
	}
	ok(hi <= 30.5 * DEG && hi >= 29 * DEG, "hinge stop holds at 30 deg (max %.3f deg)", hi / DEG);
	ok(lo >= -30.5 * DEG, "hinge stop holds at -30 deg (min %.3f deg)", lo / DEG);
	msk_sim_free(s);
	msk_model_free(m);
}

static void test_ball_stops(void)
{
	msk_model *m = chain(0);
	msk_sim_opts o;
	msk_sim *s = NULL;
	msk_err err;
	double q0[4] = { 0, 0, 0, 0 }, qd0[4] = { 4, -3, 2.5, 0 }, mx[3] = { -9, -9, -9 }, mn[3] = { 9, 9, 9 };
	int i, k;
	for (k = 0; k < 3; k++) { m->coord[k].clamped = 1; m->coord[k].lo = -20 * DEG; m->coord[k].hi = 25 * DEG; }
	msk_sim_opts_default(&o);
	o.stop_k = 0;          /* rigid stops */
	o.q0 = q0; o.qd0 = qd0;
	if (msk_sim_new(m, &o, &s, &err)) { ok(0, "%s", err.msg); return; }
	for (i = 0; i < 2000; i++) {
		if (msk_sim_step(s, &err)) break;
		for (k = 0; k < 3; k++) {
			double x = msk_sim_q(s)[k];
			if (x > mx[k]) mx[k] = x;
			if (x < mn[k]) mn[k] = x;
		}
	}
	for (k = 0; k < 3; k++)
		ok(mx[k] <= 26 * DEG && mn[k] >= -21 * DEG && (mx[k] > 24 * DEG || mn[k] < -19 * DEG),
		   "ball stop on %s holds its range -20..25 deg (min %.2f, max %.2f deg)", m->coord[k].name, mn[k] / DEG, mx[k] / DEG);
	msk_sim_free(s);
	msk_model_free(m);
}

/* soft stop: the pendulum comes to rest against its lower stop at 10 deg;
 * the stop is a spring kp beyond the range, so the rest angle solves
 * kp (lo - th) = M g L sin(th) */
static void test_soft_stop(void)
{
	msk_model *m = pendulum(2.0, 0.5, 0.01);
	msk_sim_opts o;
	msk_sim *s = NULL;
	msk_err err;
	double q0 = 20 * DEG, lo = 10 * DEG, th = lo, kp = MSK_SIM_STOP_K, MgL = 2.0 * G * 0.5, x;
	int i, k;
	m->coord[0].clamped = 1;
	m->coord[0].lo = lo;
	m->coord[0].hi = 90 * DEG;
	for (k = 0; k < 50; k++) th -= (kp * (th - lo) + MgL * sin(th)) / (kp + MgL * cos(th));
	msk_sim_opts_default(&o);
	o.q0 = &q0;
	if (msk_sim_new(m, &o, &s, &err)) { ok(0, "%s", err.msg); return; }
	for (i = 0; i < 4000; i++) if (msk_sim_step(s, &err)) break;
	x = msk_sim_q(s)[0];
	near((lo - x) / (lo - th), 1, 0.01, "soft stop: rest %.4f deg below the 10 deg stop, spring %g N m/rad: kp (lo - th) = M g L sin th gives %.4f deg",
	     (lo - x) / DEG, kp, (lo - th) / DEG);
	msk_sim_free(s);
	msk_model_free(m);
}

/* fast mode: the ball joint's stops are penalty rows on the model's
 * coordinates (lib/sim_passive.c pas_motor).  The two-segment chain, knee locked,
 * released at hip flexion 20 deg against a lower stop at 10 deg, viscous
 * damping 1 N m s/rad, passive table off: it rests where
 * kp (lo - th) = g (m1 c1 + m2 c2) sin th (segment centres of mass 0.17 and
 * 0.5867 m below the hip) */
static void test_fast_ball_stop(void)
{
	msk_model *m = chain(0);
	msk_sim_opts o;
	msk_sim *s = NULL;
	msk_err err;
	double q0[4] = { 20 * DEG, 0, 0, 0 }, lo = 10 * DEG, th = lo, kp = MSK_SIM_STOP_K;
	double MgL = G * (9.3 * 0.17 + 3.7 * (0.4 + 0.1867)), x;
	int i, k;
	m->coord[0].clamped = 1; m->coord[0].lo = lo; m->coord[0].hi = 90 * DEG;
	m->coord[3].locked = 1; m->coord[3].def = 0;
	for (k = 0; k < 50; k++) th -= (kp * (th - lo) + MgL * sin(th)) / (kp + MgL * cos(th));
	msk_sim_opts_default(&o);
	o.fast = 1;
	o.step = MSK_SIM_FAST_STEP;
	o.no_passive = 1;
	o.damping = 1;
	o.q0 = q0;
	if (msk_sim_new(m, &o, &s, &err)) { ok(0, "fast mode, ball stop: %s", err.msg); msk_model_free(m); return; }
	for (i = 0; i < (int)(4 / MSK_SIM_FAST_STEP) && !msk_sim_step(s, &err); i++) ;
	x = msk_sim_q(s)[0];
	near((lo - x) / (lo - th), 1, 0.01, "fast mode, ball stop: rest %.4f deg below the 10 deg stop: kp (lo - th) = M g L sin th gives %.4f deg",
	     (lo - x) / DEG, (lo - th) / DEG);
	near(msk_sim_q(s)[1], 0, 1e-6, "fast mode, ball stop: hip adduction stays 0 (%.2g rad)", msk_sim_q(s)[1]);
	msk_sim_free(s);
	msk_model_free(m);
}

/* passive moment and damping: a pendulum whose coordinate is called
 * mtp_angle_r gets the table's linear spring k = 25 N m/rad and damping
 * d = 2 N m s/rad: I th'' + d th' + (k + M g L) th = 0 at small angles:
 * damped period 2 pi / (wn sqrt(1 - z^2)), successive maxima in the ratio
 * exp(-2 pi z / sqrt(1 - z^2)) */
static void test_passive(void)
{
	msk_model *m = pendulum(2.0, 0.5, 0.01);
	msk_sim_opts o;
	msk_sim *s = NULL;
	msk_err err;
	double q0 = 0.5 * DEG, I = 0.01 + 2.0 * 0.25, k = 25 + 2.0 * G * 0.5, d = 2, wn = sqrt(k / I), z = d / (2 * sqrt(k * I));
	double Td = 2 * PI / (wn * sqrt(1 - z * z)), ratio = exp(-2 * PI * z / sqrt(1 - z * z)), tmax[3], xmax[3], p1, p2;
	int i, n = 0;
	snprintf(m->coord[0].name, sizeof m->coord[0].name, "mtp_angle_r");
	msk_sim_opts_default(&o);
	o.step = 0.25e-3;
	o.q0 = &q0;
	if (msk_sim_new(m, &o, &s, &err)) { ok(0, "%s", err.msg); return; }
	p2 = p1 = msk_sim_q(s)[0];
	near(msk_sim_passive_moment(s, 0, 0.1), -2.5, 1e-12, "mtp_angle_r passive moment at 0.1 rad: -25 N m/rad x 0.1 rad");
	for (i = 0; i < 20000 && n < 3; i++) {
		double x;
		if (msk_sim_step(s, &err)) break;
		x = msk_sim_q(s)[0];
		if (i > 2 && p1 > p2 && p1 >= x) { tmax[n] = msk_sim_time(s) - o.step; xmax[n] = p1; n++; }
		p2 = p1; p1 = x;
	}
	ok(n == 3, "passive spring-damper: three maxima found");
	if (n == 3) {
		near((tmax[2] - tmax[1]) / Td, 1, 0.01, "damped period %.4f s vs 2 pi / (wn sqrt(1 - z^2)) = %.4f s (z = %.3f)", tmax[2] - tmax[1], Td, z);
		near((xmax[2] / xmax[1]) / ratio, 1, 0.01, "decay per period %.4f vs exp(-2 pi z / sqrt(1 - z^2)) = %.4f", xmax[2] / xmax[1], ratio);
	}
	msk_sim_free(s);
	/* -P: no passive moment */
	o.no_passive = 1;
	if (msk_sim_new(m, &o, &s, &err)) { ok(0, "%s", err.msg); return; }
	near(msk_sim_passive_moment(s, 0, 0.1), 0, 0, "no_passive: no passive moment");
	msk_sim_free(s);
	msk_model_free(m);
}

/* divergence: reported with the time and the joint, as MSK_EDIVERGE */
static void test_divergence(void)
{
	msk_model *m = pendulum(2.0, 0.5, 0.01);
	msk_sim_opts o;
	msk_sim *s = NULL;
	msk_err err;
	double q0 = 90 * DEG;
	int i, rc = 0;
	msk_sim_opts_default(&o);
	o.q0 = &q0;
	o.speed_max = 2.0;     /* rad/s: the pendulum reaches 4.6 rad/s at the bottom */
	memset(&err, 0, sizeof err);
	if (msk_sim_new(m, &o, &s, &err)) { ok(0, "%s", err.msg); return; }
	for (i = 0; i < 2000 && !rc; i++) rc = msk_sim_step(s, &err);
	ok(rc == MSK_EDIVERGE, "speed limit trips: MSK_EDIVERGE (%d)", rc);
	ok(strstr(err.msg, "joint pin") && strstr(err.msg, "theta") && strstr(err.msg, "diverged at t = "), "message names time, joint and coordinate: %s", err.msg);
	msk_sim_free(s);
	msk_model_free(m);
}

/* states and models that reached ODE's abort(): refused or reported, never
 * an abort, and ODE usable afterwards (issue 13, item 3) */
static void test_hostile(void)
{
	msk_model *m = pendulum(2.0, 0.5, 0.01);
	msk_sim_opts o;
	msk_sim *s = NULL;
	msk_err err;
	double q0 = 1e4, qd0 = 1e308, g = m->gravity[1], mass = m->body[1].mass, u[2] = { 0, 0 };
	int i, rc = 0;
	msk_sim_opts_default(&o);
	o.qd0 = &qd0;
	memset(&err, 0, sizeof err);
	rc = msk_sim_new(m, &o, &s, &err);
	ok(rc == MSK_ERANGE && !s && strstr(err.msg, "theta") && strstr(err.msg, "initial speed"), "initial speed 1e308 rad/s: MSK_ERANGE naming the coordinate (%d): %s", rc, err.msg);
	o.qd0 = NULL;
	o.q0 = &q0;
	rc = msk_sim_new(m, &o, &s, &err);
	ok(rc == MSK_ERANGE && !s && strstr(err.msg, "theta") && strstr(err.msg, "initial value"), "initial coordinate 1e4 rad: MSK_ERANGE (%d): %s", rc, err.msg);
	o.q0 = NULL;
	o.damping = NAN;
	rc = msk_sim_new(m, &o, &s, &err);
	ok(rc == MSK_ERANGE && !s, "damping NaN: MSK_ERANGE (%d): %s", rc, err.msg);
	o.damping = -1;
	m->gravity[1] = -1e308;
	rc = msk_sim_new(m, &o, &s, &err);
	if (!rc) rc = msk_sim_start(s, u, &err);
	for (i = 0; i < 10 && !rc; i++) rc = msk_sim_step(s, &err);
	ok(rc == MSK_EDIVERGE && strstr(err.msg, "gravity"), "gravity 1e308: MSK_EDIVERGE, no abort (%d): %s", rc, err.msg);
	msk_sim_free(s); s = NULL;
	m->gravity[1] = g;
	m->body[1].mass = 1e308;
	rc = msk_sim_new(m, &o, &s, &err);
	if (!rc) rc = msk_sim_start(s, u, &err);
	for (i = 0; i < 10 && !rc; i++) rc = msk_sim_step(s, &err);
	ok(rc < 0, "mass 1e308: an error, no abort (%d): %s", rc, err.msg);
	msk_sim_free(s); s = NULL;
	m->body[1].mass = mass;
	/* ODE is still usable: the pendulum runs 100 steps */
	rc = msk_sim_new(m, &o, &s, &err);
	for (i = 0; i < 100 && !rc; i++) rc = msk_sim_step(s, &err);
	ok(rc == 0 && fabs(msk_sim_time(s) - 0.1) < 1e-12, "after those errors a simulation runs (%d)", rc);
	near(msk_sim_input_time(s), 0.1005, 1e-12, "msk_sim_input_time: the next step's midpoint");
	msk_sim_free(s);
	msk_model_free(m);
	{
		double ua[3] = { 0, 1, 2 }, ub[3] = { 1, 3, 6 }, v[3] = { -1, -1, -1 };
		int idx[1] = { 1 };
		msk_sim_input_at(2, 1, ua, 2, ub, 3, NULL, v);
		ok(v[0] == 0.5 && v[1] == 2 && v[2] == 4, "msk_sim_input_at halfway: %g %g %g", v[0], v[1], v[2]);
		msk_sim_input_at(0, 1, ua, 2, ub, 3, NULL, v);
		ok(v[0] == 0 && v[1] == 1 && v[2] == 2, "msk_sim_input_at before the first sample: held at it");
		msk_sim_input_at(9, 1, ua, 2, ub, 3, NULL, v);
		ok(v[0] == 1 && v[1] == 3 && v[2] == 6, "msk_sim_input_at after the second sample: held at it");
		v[0] = v[1] = v[2] = -1;
		msk_sim_input_at(1.5, 1, ua, 2, ub, 1, idx, v);
		ok(v[0] == -1 && v[1] == 1.5 && v[2] == -1, "msk_sim_input_at sets only the indices given");
	}
}

static msk_model *default_model(void)
{
	msk_model *m = NULL;
	msk_err err;
	if (msk_model_open("default", &m, &err)) { printf("# cannot open the default model: %s\n", err.msg); return NULL; }
	return m;
}

/* a muscle at locked posture: 1 s of full excitation reaches the isometric force */
static void test_isometric(msk_model *m)
{
	msk_sim_opts o;
	msk_sim *s = NULL;
	msk_err err;
	double *u = calloc((size_t)m->nmus, sizeof(double)), fi = 0;
	const char *names[] = { "vasint_r", "soleus_r", "bflh_r" };
	int c, i, k, rc = 0;
	msk_sim_mus mo;
	int *saved = malloc(sizeof(int) * (size_t)m->ncoord);
	for (c = 0; c < m->ncoord; c++) { saved[c] = m->coord[c].locked; m->coord[c].locked = 1; }
	msk_sim_opts_default(&o);
	if (msk_sim_new(m, &o, &s, &err)) { ok(0, "locked model: %s", err.msg); free(u); free(saved); return; }
	msk_sim_start(s, u, &err);
	for (k = 0; k < 3; k++) u[msk_model_muscle(m, names[k])] = 1;
	msk_sim_set_excitation(s, u);
	for (i = 0; i < 1000 && !rc; i++) rc = msk_sim_step(s, &err);
	ok(rc == 0, "1 s at locked posture (%s)", rc ? err.msg : "ok");
	for (k = 0; k < 3; k++) {
		int mi = msk_model_muscle(m, names[k]);
		msk_sim_muscle(s, mi, &mo);
		msk_mtu_isometric(&m->mus[mi], mo.lmt, 1, NULL, NULL, NULL);
		{
			msk_mtu_out io;
			msk_mtu_isometric(&m->mus[mi], mo.lmt, 1, NULL, NULL, &io);
			fi = io.ft;
		}
		near(mo.ft / fi, 1, 1e-3, "%s: tendon force after 1 s at full excitation %.2f N vs msk_mtu_isometric %.2f N", names[k], mo.ft, fi);
		near(mo.a, 1, 1e-3, "%s: activation reaches 1", names[k]);
	}
	msk_sim_free(s);
	for (c = 0; c < m->ncoord; c++) m->coord[c].locked = saved[c];
	free(u); free(saved);
}

/* generalised inertia of the bodies below joint-child body root about coordinate c
 * at q: sum m |dx_com/dq|^2 + w' I w (w = dR/dq R' in the body frame), by
 * central differences of msk_kin_poses (coupled coordinates follow) */
static double gen_inertia(const msk_model *m, int root, int c, const double *q)
{
	double *qa = malloc(sizeof(double) * (size_t)m->ncoord), *qb = malloc(sizeof(double) * (size_t)m->ncoord), I = 0, e = 1e-6;
	msk_pose *Pa = malloc(sizeof(msk_pose) * (size_t)m->nbody), *Pb = malloc(sizeof(msk_pose) * (size_t)m->nbody);
	int b, i, k;
	memcpy(qa, q, sizeof(double) * (size_t)m->ncoord);
	memcpy(qb, q, sizeof(double) * (size_t)m->ncoord);
	qa[c] += e; qb[c] -= e;
	msk_model_couple(m, qa);
	msk_model_couple(m, qb);
	msk_kin_poses(m, qa, Pa);
	msk_kin_poses(m, qb, Pb);
	for (b = 1; b < m->nbody; b++) {
		const msk_body *B = &m->body[b];
		double xa[3], xb[3], v[3], W[9], w[3], wl[3], Ib[9], Iw[3];
		int a = b, below = 0;
		while (a > 0) { if (a == root) { below = 1; break; } a = m->joint[m->body[a].joint].parent; }
		if (!below) continue;
		msk_pose_apply(&Pa[b], B->com, xa);
		msk_pose_apply(&Pb[b], B->com, xb);
		for (i = 0; i < 3; i++) v[i] = (xa[i] - xb[i]) / (2 * e);
		/* W = Ra Rb' = I + 2 e [w]x */
		for (i = 0; i < 3; i++)
			for (k = 0; k < 3; k++)
				W[3 * i + k] = Pa[b].R[3 * i] * Pb[b].R[3 * k] + Pa[b].R[3 * i + 1] * Pb[b].R[3 * k + 1] + Pa[b].R[3 * i + 2] * Pb[b].R[3 * k + 2];
		w[0] = (W[7] - W[5]) / (4 * e); w[1] = (W[2] - W[6]) / (4 * e); w[2] = (W[3] - W[1]) / (4 * e);
		for (i = 0; i < 3; i++) wl[i] = Pa[b].R[i] * w[0] + Pa[b].R[3 + i] * w[1] + Pa[b].R[6 + i] * w[2];
		Ib[0] = B->inertia[0]; Ib[4] = B->inertia[1]; Ib[8] = B->inertia[2];
		Ib[1] = Ib[3] = B->inertia[3]; Ib[2] = Ib[6] = B->inertia[4]; Ib[5] = Ib[7] = B->inertia[5];
		for (i = 0; i < 3; i++) Iw[i] = Ib[3 * i] * wl[0] + Ib[3 * i + 1] * wl[1] + Ib[3 * i + 2] * wl[2];
		I += B->mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + wl[0] * Iw[0] + wl[1] * Iw[1] + wl[2] * Iw[2];
	}
	free(qa); free(qb); free(Pa); free(Pb);
	return I;
}

/* lock every coordinate of m except those named (NULL-terminated), at their
 * value in q (saved[] keeps the old locked/def for restore_locks) */
static void lock_all_but(msk_model *m, const char *const *keep, const double *q, int *saved, double *sdef)
{
	int c, k;
	for (c = 0; c < m->ncoord; c++) {
		int kp = 0;
		saved[c] = m->coord[c].locked; sdef[c] = m->coord[c].def;
		for (k = 0; keep[k]; k++) if (!strcmp(keep[k], m->coord[c].name)) kp = 1;
		if (kp || m->coord[c].indep >= 0) continue;
		m->coord[c].locked = 1;
		m->coord[c].def = q[c];
	}
}
static void restore_locks(msk_model *m, const int *saved, const double *sdef)
{
	int c;
	for (c = 0; c < m->ncoord; c++) { m->coord[c].locked = saved[c]; m->coord[c].def = sdef[c]; }
}

/* quadriceps with the femur static (hip locked: femur merged into the fixed
 * pelvis): the patella force still turns the knee.  Knee free at 60 deg,
 * everything else locked (shank + foot one rigid body), passive moments off:
 * the first step's acceleration with the vasti at full excitation minus the
 * one with none is the vasti's moment over the knee's generalised inertia,
 * sum(M(a=1) - M(a=amin)) / I, M from msk_iso_eval (held-tangent-point
 * moment arm x static-equilibrium tendon force, the sim's initial state),
 * I from finite differences of the kinematics (tibia, talus, calcn, toes). */
static void test_quad_static(msk_model *m)
{
	static const char *const keep[] = { "knee_angle_r", NULL };
	static const char *const vas[] = { "vasint_r", "vaslat_r", "vasmed_r" };
	int nc = m->ncoord, kc = msk_model_coord(m, "knee_angle_r"), *saved = malloc(sizeof(int) * (size_t)nc), r, k, i, rc = 0;
	double *q = malloc(sizeof(double) * (size_t)nc), *sdef = malloc(sizeof(double) * (size_t)nc);
	double *u = calloc((size_t)m->nmus, sizeof(double)), qdd[3], qend[3], dM = 0, I;
	msk_sim_opts o;
	msk_err err;
	msk_model_default_q(m, q);
	q[kc] = 60 * DEG;
	msk_model_couple(m, q);
	lock_all_but(m, keep, q, saved, sdef);
	for (k = 0; k < 3; k++) {
		int mi = msk_model_muscle(m, vas[k]);
		double m1, p1, m0, p0;
		msk_iso_eval(m, kc, q, 1, 0, 1, &mi, NULL, NULL, &m1, &p1, NULL);
		msk_iso_eval(m, kc, q, msk_act_clip(&m->mus[mi], 0), 0, 1, &mi, NULL, NULL, &m0, &p0, NULL);
		dM += m1 + p1 - m0 - p0;
	}
	I = gen_inertia(m, msk_model_body(m, "tibia_r"), kc, q);
	/* r = 0: nothing excited; 1: the three vasti; 2: vastus lateralis alone */
	for (r = 0; r < 3 && !rc; r++) {
		msk_sim *s = NULL;
		memset(u, 0, sizeof(double) * (size_t)m->nmus);
		if (r == 1) for (k = 0; k < 3; k++) u[msk_model_muscle(m, vas[k])] = 1;
		if (r == 2) u[msk_model_muscle(m, "vaslat_r")] = 1;
		msk_sim_opts_default(&o);
		o.step = 0.25e-3;
		o.no_passive = 1;
		o.damping = 0;
		o.q0 = q;
		if ((rc = msk_sim_new(m, &o, &s, &err)) || (rc = msk_sim_start(s, u, &err))) { ok(0, "hip locked, knee free: %s", err.msg); break; }
		if (r == 0) ok(!msk_sim_coord_free(s, msk_model_coord(m, "hip_flexion_r")) && msk_sim_coord_free(s, kc), "hip locked, knee free");
		rc = msk_sim_step(s, &err);
		qdd[r] = msk_sim_qdd(s)[kc];
		for (i = 1; i < 200 && !rc; i++) rc = msk_sim_step(s, &err);
		ok(rc == 0, "hip locked, knee free, run %d: 50 ms (%s)", r, rc ? err.msg : "ok");
		qend[r] = msk_sim_q(s)[kc];
		msk_sim_free(s);
	}
	if (!rc) {
		printf("# knee at 60 deg, hip locked: vasti moment %.3f N m (msk_iso_eval, a = 1 minus a = amin), shank+foot inertia about the knee %.5f kg m^2\n", dM, I);
		ok(qdd[2] < qdd[0] - 1 && qend[2] < qend[0] - 1 * DEG,
		   "hip locked: vastus lateralis extends the knee (initial accel %.1f vs %.1f deg/s^2; knee %.2f vs %.2f deg after 50 ms)",
		   qdd[2] / DEG, qdd[0] / DEG, qend[2] / DEG, qend[0] / DEG);
		/* the same tendon forces (static equilibrium at a = 1) and moment
		 * arms (held tangent points: msk_iso_eval's 4th-order difference at
		 * 0.5 deg, error ~1e-7, vs the sim's virtual work with the patella
		 * derivative by a central difference); the inertias differ by the
		 * screw axis' pitch, which ODE's hinge leaves out (m p^2 / I: ~1e-5
		 * for p ~ 1 mm/rad); the superposed gravity and ligament terms cancel
		 * exactly at rest.  Measured 2e-6: 1e-4 */
		near((qdd[1] - qdd[0]) / (dM / I), 1, 1e-4,
		     "hip locked, knee at 60 deg: vasti add %.2f rad/s^2 of knee acceleration vs moment/inertia %.3f N m / %.5f kg m^2 = %.2f rad/s^2",
		     qdd[1] - qdd[0], dM, I, dM / I);
	}
	restore_locks(m, saved, sdef);
	free(q); free(sdef); free(saved); free(u);
}

/* the ankle-only pendulum of the default model (every other coordinate
 * locked, no muscles, the ankle unclamped so that no stop acts).  Passive
 * moments, damping off: the stepper (ODE's symplectic Euler on an exact
 * hinge) keeps the energy at the turning points (qd = 0) to O(h^2); between
 * them E oscillates by O(h) (the modified energy of symplectic Euler,
 * h qd dV/dq / 2): no drift.  Passive moments on (the defaults): the energy
 * change is the work of the passive moment and damping, whatever the step. */
static void test_ankle_energy(msk_model *m)
{
	static const char *const keep[] = { "ankle_angle_r", NULL };
	int nc = m->ncoord, ac = msk_model_coord(m, "ankle_angle_r"), *saved = malloc(sizeof(int) * (size_t)nc);
	int *ph = malloc(sizeof(int) * (size_t)m->nmus), r, i, cl = m->coord[ac].clamped, rc = 0;
	double *q = malloc(sizeof(double) * (size_t)nc), *sdef = malloc(sizeof(double) * (size_t)nc);
	double dmid[2] = { 0, 0 }, dturn[2] = { 0, 0 }, Kmax[2] = { 0, 0 }, W = 0, dE = 0;
	msk_sim_opts o;
	msk_err err;
	msk_model_default_q(m, q);
	q[ac] = 25 * DEG;
	lock_all_but(m, keep, q, saved, sdef);
	for (i = 0; i < m->nmus; i++) { ph[i] = m->mus[i].placeholder; m->mus[i].placeholder = 1; }
	m->coord[ac].clamped = 0;
	for (r = 0; r < 3 && !rc; r++) {
		msk_sim *s = NULL;
		double h = r == 1 ? 0.25e-3 : 1e-3, T = r == 2 ? 0.15 : 1.0, E0, Ep, qdp = 0, qp, K;
		msk_sim_opts_default(&o);
		o.step = r == 2 ? 0.25e-3 : h;
		o.q0 = q;
		if (r < 2) { o.no_passive = 1; o.damping = 0; }
		if ((rc = msk_sim_new(m, &o, &s, &err))) { ok(0, "ankle pendulum: %s", err.msg); break; }
		E0 = Ep = msk_sim_energy(s, NULL, NULL);
		qp = msk_sim_q(s)[ac];
		for (i = 0; i < (int)(T / o.step + 0.5) && !rc; i++) {
			double E, qd, qn;
			if ((rc = msk_sim_step(s, &err))) break;
			E = msk_sim_energy(s, &K, NULL);
			qd = msk_sim_qd(s)[ac]; qn = msk_sim_q(s)[ac];
			if (r == 2) {
				/* passive work: elastic by the trapezoid rule, damping d qd^2 h */
				W += 0.5 * (msk_sim_passive_moment(s, ac, qn) + msk_sim_passive_moment(s, ac, qp)) * (qn - qp) - 0.1 * qd * qd * o.step;
				dE = E - E0;
			} else {
				if (K > Kmax[r]) Kmax[r] = K;
				if (fabs(E - E0) > dmid[r]) dmid[r] = fabs(E - E0);
				if (qdp * qd < 0) {
					double Et = Ep + qdp / (qdp - qd) * (E - Ep);
					if (fabs(Et - E0) > dturn[r]) dturn[r] = fabs(Et - E0);
				}
			}
			qdp = qd; Ep = E; qp = qn;
		}
		ok(rc == 0, "ankle pendulum, %s, h = %g ms: %g s (%s)", r < 2 ? "passive moments off" : "passive moments on", o.step * 1e3, T, rc ? err.msg : "ok");
		msk_sim_free(s);
	}
	if (!rc) {
		/* measured: 1.1e-5 of the swing's kinetic energy at 1 ms */
		ok(dturn[0] / Kmax[0] < 1e-4, "ankle pendulum, passive off, h = 1 ms: energy at the turning points within 0.01 %% over 1 s (%.3g J of %.4f J: %.5f %%)",
		   dturn[0], Kmax[0], 100 * dturn[0] / Kmax[0]);
		/* between them: first order, a quarter of the step a quarter of it */
		ok(dmid[1] / dmid[0] > 0.2 && dmid[1] / dmid[0] < 0.3,
		   "ankle pendulum: mid-swing energy deviation first order in h (%.4f %% at 1 ms, %.4f %% at 0.25 ms)", 100 * dmid[0] / Kmax[0], 100 * dmid[1] / Kmax[1]);
		ok(dmid[1] / Kmax[1] < 1e-3, "ankle pendulum, passive off, h = 0.25 ms: energy within 0.1 %% everywhere over 1 s (%.4f %%)", 100 * dmid[1] / Kmax[1]);
		/* the implicit passive moment differs from the trapezoid rule by O(h) */
		near(dE / W, 1, 0.01, "ankle pendulum, passive moments on: energy change over 0.15 s %.4f J = passive work %.4f J", dE, W);
	}
	m->coord[ac].clamped = cl;
	for (i = 0; i < m->nmus; i++) m->mus[i].placeholder = ph[i];
	restore_locks(m, saved, sdef);
	free(q); free(sdef); free(saved); free(ph);
}

/* the default model, pelvis fixed, hip flexors at full excitation: the same
 * run at h and h/4 agrees within 0.5 deg in every coordinate over 1 s */
static void test_convergence(msk_model *m, double *qa)
{
	msk_sim_opts o;
	double *u = calloc((size_t)m->nmus, sizeof(double));
	double maxd = 0, peak = -1, dc[64] = { 0 };
	int r, c, i, g = msk_model_group(m, "hip-flexion_r"), worst = -1, rc = 0, nkink = 0, wl = 0;
	int *kink = calloc((size_t)m->nmus, sizeof(int));
	double *lm0 = calloc((size_t)m->nmus, sizeof(double)), *Lp = calloc((size_t)m->nmus, sizeof(double));
	double *Lpp = calloc((size_t)m->nmus, sizeof(double)), dlmax = 0;
	msk_sim_mus mo;
	msk_err err;
	for (i = 0; g >= 0 && i < m->group[g].n; i++) u[m->group[g].mus[i]] = 1;
	ok(g >= 0, "group hip-flexion_r exists");
	for (r = 0; r < 2; r++) {
		msk_sim *s = NULL;
		int per = r ? 40 : 10, n = 100 * per, k = 0;
		msk_sim_opts_default(&o);
		o.step = r ? MSK_SIM_STEP / 4 : MSK_SIM_STEP;
		o.step = 0.01 / per;
		if (msk_sim_new(m, &o, &s, &err)) { ok(0, "%s", err.msg); break; }
		msk_sim_start(s, u, &err);
		for (i = 1; i <= n && !rc; i++) {
			int check = r == 0 && (i == 50 || i == 300);
			if (check) for (c = 0; c < m->nmus; c++) { msk_sim_muscle(s, c, &mo); lm0[c] = mo.lm; }
			rc = msk_sim_step(s, &err);
			if (check) {
				/* the fibre step is implicit Euler on msk_mtu_deriv: lm1 = lm0 + h f(lmt1, vmt1, a1, lm1) */
				double worstf = 0;
				for (c = 0; c < m->nmus; c++) {
					double dl;
					if (m->mus[c].placeholder) continue;
					msk_sim_muscle(s, c, &mo);
					if (msk_mtu_deriv(&m->mus[c], mo.lmt, mo.vmt, mo.a, mo.lm, &dl, NULL)) { worstf = 1; break; }
					if (fabs(mo.lm - lm0[c] - o.step * dl) / m->mus[c].lopt > worstf) worstf = fabs(mo.lm - lm0[c] - o.step * dl) / m->mus[c].lopt;
				}
				ok(worstf < 1e-9, "t = %g s: every fibre length solves implicit Euler on msk_mtu_deriv (worst residual %.2g lopt)", msk_sim_time(s), worstf);
			}
			if (r == 0) {
				/* held paths vs the exact path at the same q: second order in
				 * path_tol; steps where the exact path itself has a kink (a wrap
				 * switching, 2nd difference > 0.05 mm) are left out for 0.2 s */
				double qq[64];
				memcpy(qq, msk_sim_q(s), sizeof(double) * (size_t)m->ncoord);
				for (c = 0; c < m->nmus; c++) {
					double L;
					if (m->mus[c].placeholder) continue;
					L = msk_path_length(m, 0, c, qq);
					if (i > 2 && fabs(L - 2 * Lp[c] + Lpp[c]) > 5e-5) { kink[c] = 200; nkink++; }
					Lpp[c] = Lp[c]; Lp[c] = L;
					if (kink[c] > 0) { kink[c]--; continue; }
					msk_sim_muscle(s, c, &mo);
					if (fabs(mo.lmt - L) > dlmax) { dlmax = fabs(mo.lmt - L); wl = c; }
				}
			}
			if (i % per == 0) {
				k = i / per;
				for (c = 0; c < m->ncoord; c++) {
					double v = msk_sim_q(s)[c];
					if (r == 0) qa[(size_t)k * m->ncoord + c] = v;
					else if (msk_sim_coord_free(s, c)) {
						double d = fabs(v - qa[(size_t)k * m->ncoord + c]);
						if (c < 64 && d > dc[c]) dc[c] = d;
						if (d > maxd) { maxd = d; worst = c; }
					}
				}
				if (r == 0 && msk_sim_q(s)[msk_model_coord(m, "hip_flexion_r")] > peak)
					peak = msk_sim_q(s)[msk_model_coord(m, "hip_flexion_r")];
			}
		}
		ok(rc == 0, "default model, hip-flexion_r at full excitation, 1 s at h = %g ms (%s)", o.step * 1e3, rc ? err.msg : "ok");
		if (r == 0)
			ok(dlmax < 0.05e-3, "held muscle paths (path_tol %.2f deg): MTU length within 0.05 mm of the exact path at every step (largest %.4f mm, %s; %d wrap kinks left out)",
			   o.path_tol / DEG, dlmax * 1e3, m->mus[wl].name, nkink);
		msk_sim_free(s);
	}
	/* passive joint moments and soft stops make the distal segments and the
	 * hip rotation smooth: every free coordinate must converge */
	for (c = 0; c < m->ncoord && c < 64; c++)
		if (dc[c] > 0)
			printf("# convergence h = 1 ms vs 0.25 ms over 1 s: %s max difference %.3f deg\n", m->coord[c].name, dc[c] / DEG);
	ok(maxd < 0.5 * DEG, "convergence: every free coordinate at h = 1 ms vs 0.25 ms within 0.5 deg over 1 s (largest %.3f deg, %s)",
	   maxd / DEG, worst >= 0 ? m->coord[worst].name : "-");
	c = msk_model_coord(m, "hip_flexion_r");
	ok(c >= 0 && c < 64 && dc[c] < 0.5 * DEG, "convergence: hip_flexion_r at h = 1 ms vs 0.25 ms within 0.5 deg over 1 s (%.3f deg)", dc[c] / DEG);
	/* earlier verified output (share/data/validation_golden.tsv holds the
	 * same run through fesgen | simulate for make report): a change of the
	 * model or the integrator that moves it by more than 1e-3 deg fails */
	near(peak / DEG, GOLD_PEAK, 1e-3, "Fig. 15 run: peak hip flexion = the golden %.6f deg (paper Fig. 15: 73 deg)", GOLD_PEAK);
	printf("# peak hip flexion with hip-flexion_r at full excitation over 1 s: %.2f deg (paper Fig. 15: 73 deg)\n", peak / DEG);
	free(u); free(kink); free(lm0); free(Lp); free(Lpp);
}

/* the fit against the exact paths at random postures (a fixed LCG) over
 * the coordinate ranges: lengths and moment arms (-dL/dq of the fit) vs
 * msk_path_length and msk_path_moment_arm */
static double lcg(unsigned long *x)
{
	*x = *x * 6364136223846793005UL + 1442695040888963407UL;
	return (double)(*x >> 11) / 9007199254740992.0;
}

static void test_fit(msk_model *m, const msk_surr *S)
{
	/* elements with smooth exact paths (no wrap switching in range): the
	 * spline's interpolation error (O(dx^4), dx = 2.5-15 deg) is far below
	 * 0.05 mm; the moment arm also carries the difference between -dL/dq
	 * and msk's held-tangent-point moment arm (up to ~1 mm over ellipsoid
	 * wraps, none on these) */
	static const char *smooth[] = { "vasint_r", "bfsh_r", "soleus_r", "tibant_r", "gasmed_r", "semimem_r", "glmed1_r", "addlong_l", "edl_l", NULL };
	double *q0 = malloc(sizeof(double) * (size_t)m->ncoord), *q = malloc(sizeof(double) * (size_t)m->ncoord);
	double el = 0, er = 0, erd = 0, ell = 0, erl = 0, rms = 0, wl = 0, sl = 0, sr = 0;
	int it, i, k, c, n = 0, wi = 0, np = 25, wr = 0;
	unsigned long seed = 12345;
	msk_model_default_q(m, q0);
	ok(msk_surr_nodes(S) > 1000, "fit built: %ld exact path postures in %.3f s", msk_surr_nodes(S), msk_surr_build_time(S));
	for (it = 0; it < np; it++) {
		memcpy(q, q0, sizeof(double) * (size_t)m->ncoord);
		for (c = 0; c < m->ncoord; c++)
			if (!m->coord[c].locked && m->coord[c].indep < 0) q[c] = m->coord[c].lo + (m->coord[c].hi - m->coord[c].lo) * lcg(&seed);
		msk_model_couple(m, q);
		for (k = 0; k < 2; k++)
			for (i = 0; i < (k ? m->nlig : m->nmus); i++) {
				int cc[MSK_SURR_MAXD], d = msk_surr_cross(S, k, i, cc), a, sm = k == 1;
				double r[MSK_SURR_MAXD], L, Le;
				if (!k && m->mus[i].placeholder) continue;
				for (a = 0; !k && smooth[a]; a++) if (!strcmp(smooth[a], m->mus[i].name)) sm = 1;
				L = msk_surr_eval(S, k, i, q, r);
				Le = msk_path_length(m, k, i, q);
				rms += (L - Le) * (L - Le); n++;
				if (fabs(L - Le) > wl) { wl = fabs(L - Le); wi = k ? -1 - i : i; }
				if (k) { if (fabs(L - Le) > ell) ell = fabs(L - Le); }
				else if (sm && fabs(L - Le) > el) el = fabs(L - Le);
				for (a = 0; a < d && (sm || it < 5); a++) {
					double ra = msk_path_moment_arm(m, k, i, cc[a], q), e = fabs(r[a] - ra);
					if (k) { if (e > erl) erl = e; }
					else if (sm) {
						/* -dL/dq of the exact path by a central difference */
						double qq[64], Lp, Lm, hd = 1e-4;
						memcpy(qq, q, sizeof(double) * (size_t)m->ncoord);
						qq[cc[a]] += hd; msk_model_couple(m, qq); Lp = msk_path_length(m, k, i, qq);
						qq[cc[a]] -= 2 * hd; msk_model_couple(m, qq); Lm = msk_path_length(m, k, i, qq);
						if (fabs(r[a] + (Lp - Lm) / (2 * hd)) > erd) { erd = fabs(r[a] + (Lp - Lm) / (2 * hd)); wr = i; }
						if (e > er) er = e;
					}
					if (!sm) { sr += e * e; sl++; }
				}
			}
	}
	rms = sqrt(rms / n);
	printf("# fit vs exact path at %d random postures: length rms %.4f mm, largest %.3f mm (%s: the exact path jumps there, a wrap switching)\n",
	       np, rms * 1e3, wl * 1e3, wi >= 0 ? m->mus[wi].name : m->lig[-1 - wi].name);
	printf("# moment arms of the other muscles (first 5 postures): rms error %.3f mm\n", sl > 0 ? sqrt(sr / sl) * 1e3 : 0);
	ok(ell < 1e-6, "fit: ligament lengths within 0.001 mm of the exact path (largest %.2g mm)", ell * 1e3);
	ok(erl < 1e-5, "fit: ligament moment arms within 0.01 mm of msk_path_moment_arm (largest %.2g mm)", erl * 1e3);
	ok(el < 5e-5, "fit: smooth muscle paths (vasint, bfsh, soleus, tibant, gasmed, semimem, glmed1, addlong, edl) within 0.05 mm (largest %.4f mm)", el * 1e3);
	/* the spline's derivative error is O(dx^3): dx = 15 deg on the 4-D grids */
	ok(erd < 5e-4, "fit: their moment arms within 0.5 mm of -dL/dq of the exact path (largest %.4f mm, %s)", erd * 1e3, m->mus[wr].name);
	ok(er < 1e-3, "fit: and within 1 mm of msk_path_moment_arm (tangent points held: differs from -dL/dq over ellipsoid wraps; largest %.4f mm)", er * 1e3);
	ok(rms < 1e-4, "fit: every MTU and ligament length, rms error %.4f mm < 0.1 mm", rms * 1e3);
	free(q0); free(q);
}

/* fast mode: the Fig. 15 run (hip-flexion_r at full excitation, 1 s) at
 * MSK_SIM_FAST_STEP and a quarter of it: every free coordinate within
 * 0.5 deg; the fibres solve BDF2; and the fast run vs the default mode at
 * 1 ms (qd: every 10 ms) within 1.2 deg.  The bound is the sum of measured
 * parts, measured before the step was made second order in both modes:
 * the default mode's own error at 1 ms (0.32 deg vs 0.25 ms, ~0.43 deg to
 * the limit h -> 0), the fast mode's at 2.5 ms (0.43 deg vs 0.625 ms), and
 * the model difference of fitted paths as joint torques (0.31 deg: fast at
 * 1.25 ms vs default at 0.25 ms); measured then 0.77 deg, now 0.32. */
static void test_fast(msk_model *m, const msk_surr *S, const double *qd)
{
	msk_sim_opts o;
	double *u = calloc((size_t)m->nmus, sizeof(double)), *qa = malloc(sizeof(double) * (size_t)m->ncoord * 101);
	double *lmm = calloc((size_t)m->nmus * 2, sizeof(double)), *lm0 = lmm + m->nmus;
	double maxd = 0, maxdd = 0, peak = -1;
	int r, c, i, g = msk_model_group(m, "hip-flexion_r"), worst = -1, wd = -1, rc = 0;
	msk_sim_mus mo;
	msk_err err;
	for (i = 0; g >= 0 && i < m->group[g].n; i++) u[m->group[g].mus[i]] = 1;
	for (r = 0; r < 2; r++) {
		msk_sim *s = NULL;
		double h = r ? MSK_SIM_FAST_STEP / 4 : MSK_SIM_FAST_STEP;
		/* compared every 20 ms (a multiple of 4, 2.5, 1 and 0.625 ms) on
		 * the 10 ms grid of qd */
		int per = (int)floor(0.02 / h + 0.5), n = 50 * per;
		msk_sim_opts_default(&o);
		o.fast = 1;
		o.surr = S;
		o.step = h;
		if (msk_sim_new(m, &o, &s, &err)) { ok(0, "fast mode: %s", err.msg); break; }
		msk_sim_start(s, u, &err);
		for (i = 1; i <= n && !rc; i++) {
			int check = r == 0 && i == 60;
			if (r == 0 && (i == 59 || i == 60))
				for (c = 0; c < m->nmus; c++) { msk_sim_muscle(s, c, &mo); lmm[c] = lm0[c]; lm0[c] = mo.lm; }
			rc = msk_sim_step(s, &err);
			if (check) {
				/* BDF2: lm1 = (4 lm0 - lm_-1) / 3 + (2 h / 3) f(lmt1, vmt1, a1, lm1) */
				double worstf = 0, dl;
				for (c = 0; c < m->nmus; c++) {
					if (m->mus[c].placeholder) continue;
					msk_sim_muscle(s, c, &mo);
					if (msk_mtu_deriv(&m->mus[c], mo.lmt, mo.vmt, mo.a, mo.lm, &dl, NULL)) { worstf = 1; break; }
					dl = fabs(mo.lm - (4 * lm0[c] - lmm[c]) / 3 - 2 * h / 3 * dl) / m->mus[c].lopt;
					if (dl > worstf) worstf = dl;
				}
				/* Newton stops at a step below 1e-6 lopt in fast mode (quadratic
				 * convergence: ~6e-9 lopt left after it) */
				ok(worstf < 1e-7, "fast mode, t = %g s: every fibre length solves BDF2 on msk_mtu_deriv (worst residual %.2g lopt)", msk_sim_time(s), worstf);
			}
			if (i % per == 0) {
				int k = 2 * (i / per);
				for (c = 0; c < m->ncoord; c++) {
					double v = msk_sim_q(s)[c], d;
					if (!msk_sim_coord_free(s, c)) continue;
					if (r == 0) {
						qa[(size_t)k * m->ncoord + c] = v;
						d = fabs(v - qd[(size_t)k * m->ncoord + c]);
						if (d > maxdd) { maxdd = d; wd = c; }
					} else {
						d = fabs(v - qa[(size_t)k * m->ncoord + c]);
						if (d > maxd) { maxd = d; worst = c; }
					}
				}
				if (r == 0 && msk_sim_q(s)[msk_model_coord(m, "hip_flexion_r")] > peak) peak = msk_sim_q(s)[msk_model_coord(m, "hip_flexion_r")];
			}
		}
		ok(rc == 0, "fast mode, Fig. 15 run, 1 s at h = %g ms (%s)", h * 1e3, rc ? err.msg : "ok");
		msk_sim_free(s);
	}
	ok(maxd < 0.5 * DEG, "fast mode convergence: every free coordinate at h = %g ms vs %g ms within 0.5 deg over 1 s (largest %.3f deg, %s)",
	   MSK_SIM_FAST_STEP * 1e3, MSK_SIM_FAST_STEP * 250, maxd / DEG, worst >= 0 ? m->coord[worst].name : "-");
	ok(maxdd < 1.2 * DEG, "fast mode (%g ms) vs default mode (1 ms): every free coordinate within 1.2 deg over 1 s (largest %.3f deg, %s)",
	   MSK_SIM_FAST_STEP * 1e3, maxdd / DEG, wd >= 0 ? m->coord[wd].name : "-");
	near(peak / DEG, GOLD_PEAK_FAST, 1e-3, "fast mode, Fig. 15 run: peak hip flexion = the golden %.6f deg (default mode %.6f)", GOLD_PEAK_FAST, GOLD_PEAK);
	free(u); free(qa); free(lmm);
}

/* the bench's pulse trains (bench/bench_simulate.c): muscle i at 0.5 for
 * 0.2 s of every 0.5 s, advanced by 10 ms per muscle; the mean over the
 * step [t0, t1] (what the simulation holds over a step: second order, see
 * msk_sim_set_excitation) */
static double pulse_mean(int i, double t0, double t1)
{
	msk_train tr;
	msk_train_defaults(&tr);
	tr.period = 0.5; tr.duty = 0.4; tr.amp = 0.5;
	return msk_train_mean(&tr, t0 + 0.01 * i, t1 + 0.01 * i);
}

/* the benchmark's run: pulse trains on all 88 muscles (every joint driven
 * into its stops again and again), 1 s at the mode's default step
 * (MSK_SIM_FAST_STEP with a fit S, else MSK_SIM_STEP) and a quarter of it,
 * compared at every step of the coarse run: every free coordinate within
 * 0.5 deg */
static void test_pulses(msk_model *m, const msk_surr *S)
{
	double H = S ? MSK_SIM_FAST_STEP : MSK_SIM_STEP, maxd = 0, tw = 0;
	int r, c, i, worst = -1, rc = 0, nco = (int)floor(1.0 / H + 0.5);
	double *u = calloc((size_t)m->nmus, sizeof(double)), *qa = malloc(sizeof(double) * (size_t)m->ncoord * (size_t)(nco + 1));
	const char *mode = S ? "fast mode" : "default mode";
	msk_err err;
	for (r = 0; r < 2 && !rc; r++) {
		msk_sim *s = NULL;
		msk_sim_opts o;
		double h = r ? H / 4 : H;
		int per = r ? 4 : 1, n = nco * per, k;
		msk_sim_opts_default(&o);
		o.fast = S != NULL;
		o.surr = S;
		o.step = h;
		memset(u, 0, sizeof(double) * (size_t)m->nmus);
		if (msk_sim_new(m, &o, &s, &err) || msk_sim_start(s, u, &err)) { ok(0, "%s, pulse trains: %s", mode, err.msg); msk_sim_free(s); break; }
		for (k = 1; k <= n && !rc; k++) {
			for (i = 0; i < m->nmus; i++) u[i] = pulse_mean(i, (k - 1) * h, k * h);
			msk_sim_set_excitation(s, u);
			rc = msk_sim_step(s, &err);
			if (rc || k % per) continue;
			for (c = 0; c < m->ncoord; c++) {
				double v = msk_sim_q(s)[c], d;
				if (!msk_sim_coord_free(s, c)) continue;
				if (r == 0) qa[(size_t)(k / per) * m->ncoord + c] = v;
				else if ((d = fabs(v - qa[(size_t)(k / per) * m->ncoord + c])) > maxd) { maxd = d; worst = c; tw = k * h; }
			}
		}
		ok(rc == 0, "%s, pulse trains on all muscles, 1 s at h = %g ms (%s)", mode, h * 1e3, rc ? err.msg : "ok");
		msk_sim_free(s);
	}
	ok(maxd < 0.5 * DEG, "%s convergence, pulse trains: every free coordinate at h = %g ms vs %g ms within 0.5 deg at every step over 1 s (largest %.3f deg, %s at %.4f s)",
	   mode, H * 1e3, H * 250, maxd / DEG, worst >= 0 ? m->coord[worst].name : "-", tw);
	free(u); free(qa);
}

int main(void)
{
	msk_model *m;
	test_pendulum();
	test_initial_speed();
	test_stops();
	test_ball_stops();
	test_soft_stop();
	test_fast_ball_stop();
	test_passive();
	test_energy();
	test_free_body();
	test_free_root_coords();
	test_divergence();
	test_hostile();
	if ((m = default_model())) {
		double *qd = calloc((size_t)m->ncoord * 101, sizeof(double));
		msk_surr *S = NULL;
		msk_err err;
		test_isometric(m);
		test_quad_static(m);
		test_ankle_energy(m);
		test_convergence(m, qd);
		test_pulses(m, NULL);
		if (msk_surr_new(m, NULL, &S, &err)) ok(0, "fit of the default model: %s", err.msg);
		else {
			test_fit(m, S);
			test_fast(m, S, qd);
			test_pulses(m, S);
		}
		msk_surr_free(S);
		free(qd);
		msk_model_free(m);
	} else ok(0, "default model");
	return tap_done();
}
